"""fes-gym: Gymnasium environments for FES/motor allocation in hybrid neuroprostheses."""
__version__ = "0.1.0"
