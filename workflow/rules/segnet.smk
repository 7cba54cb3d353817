# segnet stage rules
