"""What leaves leglab: video (``render``), figures (``figures``), OpenSim Storage / motion and CSV files
(``export``).  No physics here.
"""
