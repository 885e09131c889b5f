# Network-load experiments: the grid of settings, the simulated network, the engine that flies
# each configuration, the live mode, merging shards and the report
disnode_room(sweep PUBLIC disnode::tools)
embed_text(disnode_sweep sweep_report.py kSweepReportScript)
