# The offline tools: fly, workbench, plot, inspect, record, replay and report
disnode_room(tools PUBLIC disnode::live)
embed_text(disnode_tools plot_run.py kPlotScript)
