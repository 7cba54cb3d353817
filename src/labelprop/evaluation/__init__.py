"""Tables of results, with the papers' numbers beside ours."""
