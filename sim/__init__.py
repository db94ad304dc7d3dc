"""sloshtray.sim: the MuJoCo UR3e testbed, episodes, recordings, sweeps and the command line."""
