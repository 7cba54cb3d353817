# download stage rules
