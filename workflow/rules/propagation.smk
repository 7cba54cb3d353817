# propagation stage rules
