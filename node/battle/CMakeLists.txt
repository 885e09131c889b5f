# The battlefield: this node's shots (gun bursts, missiles flown by proportional navigation),
# collisions, and the damage detonations and collisions do to its own aircraft. Pure logic over
# the dis room's tables: no sockets, no logging.
disnode_room(battle PUBLIC disnode::dis disnode::config disnode::render)
