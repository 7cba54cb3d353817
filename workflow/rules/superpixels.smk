# superpixels stage rules
