#pragma once
// Stopping on SIGINT or SIGTERM, and the monotonic-clock waits such a signal cuts short: the
// tools that run until told to stop (inspect, record, replay) poll stop_signal() between waits.
// `disnode run` takes the same signals on its event loop instead (node/run.cpp).

namespace disnode::node {

// Installs handlers that record SIGINT and SIGTERM instead of ending the process; without
// SA_RESTART, so a sleep or poll in progress returns early.
void install_stop_handlers();

// The signal that asked the program to stop, or 0 while none has come.
int stop_signal();

// CLOCK_MONOTONIC now, s.
double monotonic_now_s();

// Sleeps until a CLOCK_MONOTONIC time, s; a signal ends the sleep early.
void sleep_until_monotonic(double t_s);

}  // namespace disnode::node
