"""Training the SegNet: the paper's recipe on simulated encounters and users' labelled recordings."""
