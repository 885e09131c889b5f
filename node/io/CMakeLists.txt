# Files and processes: CSV and JSON text, starting a child process, the input error
disnode_room(io PUBLIC disnode::dynamics nlohmann_json::nlohmann_json)
