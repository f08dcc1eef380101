// Shared by every app (not installed): CLI11 flag parsing and the one place that catches errors.
//
//   int main(int argc, char** argv) {
//     CLI::App app{"what this app does"};
//     ... app.add_option(...) ...
//     return itraj::apps::run(app, argc, argv, [&] { ...; return 0; });
//   }
//
// Exit codes: 0 success; 1 usage error (bad flags; CLI11 prints the help hint);
// 2 an itraj::Error (bad input, named in the message); 3 partial success that an app defines
// (e.g. preprocess skipped corrupt records); 4 any other exception (a bug: please report).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <functional>

#include "interacttraj/core/error.h"

namespace itraj::apps {

inline int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  try {
    return body();
  } catch (const itraj::Error& e) {
    std::fprintf(stderr, "%s: error: %s\n", app.get_name().c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", app.get_name().c_str(), e.what());
    return 4;
  }
}

}  // namespace itraj::apps
