# mapping stage rules
