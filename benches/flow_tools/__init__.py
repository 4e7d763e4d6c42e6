"""Helpers of benches/flow_compare.py: the flow benchmark against lbmpy and PoreSpy + OpenPNM, one module per concern."""
