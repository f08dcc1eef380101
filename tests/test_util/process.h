// Child processes for the tests and benches that run the apps (the distributed-training tests and
// bench_distributed): a free loopback port for a rendezvous, and a binary started with a clean
// launcher environment and its output in a log file.
#pragma once

#include <sys/types.h>

#include <map>
#include <string>
#include <vector>

namespace itraj::test {

/// A TCP port on 127.0.0.1 that was free a moment ago (bound to port 0 and released); 0 when no
/// socket could be bound.
[[nodiscard]] int free_loopback_port();

/// Starts `binary args...` through /bin/sh with stdout and stderr to `log`, in this process's
/// environment without the launcher variables (RANK, WORLD_SIZE, LOCAL_RANK, MASTER_ADDR,
/// MASTER_PORT), plus `env` (an empty value leaves the variable unset). Everything is built before
/// fork(): the child of a multi-threaded process may only exec. Returns the child's pid.
pid_t spawn(const std::string& binary, const std::vector<std::string>& args,
            const std::map<std::string, std::string>& env, const std::string& log);

}  // namespace itraj::test
