"""Shared rules with no physics: argument checks (``validate``), atomic output files (``io``), executors
(``parallel``), Ctrl-C / SIGTERM handling (``interrupts``).
"""
