# The networked node: the frame loop, local flight from a controls file, the run's logs, the
# world view and the pictures drawn of it
disnode_room(live PUBLIC disnode::io disnode::net disnode::dis disnode::battle disnode::config
             disnode::render
             PRIVATE spdlog::spdlog)
