// interpret: an English description -> the map, vehicle and interaction codes, with the
// validator's findings and what was not understood (docs/interpreter.md).
//
//   interpret --text "The ego overtakes a slow truck."                 # offline (default)
//   interpret --text "..." --format json --seed 3 --regions 8 --distance-gap 10
//   ITRAJ_LLM_BASE_URL=http://127.0.0.1:8080/v1 ITRAJ_LLM_MODEL=local
//   interpret --text "..." --llm openai             # any OpenAI-compatible server (docs/llm.md)
//
//   interpret --text "..." --strict                  # exit 3 if anything was not understood
//
// --llm openai and --show-prompt need the llm module (built by default; ITRAJ_WITH_LLM=OFF leaves it
// and libcurl out, and they then fail with exit status 2 saying so).
//
// Exit status: 0 success, 1 bad flags, 2 an error (no server configured, network, an answer that
// stays wrong after the repair round, an empty description), 3 with --strict: the description had
// words or phrases the interpreter did not understand or could not place, or asked for something
// a rule forbids ("Not understood:" / "Impossible:" in the report, which is still printed).
#include <cstdio>
#include <string>

#include "common/cli.h"
#include "interacttraj/codes/code_book.h"
#include "interacttraj/core/error.h"
#include "interacttraj/text/interpreter.h"
#ifdef ITRAJ_HAVE_LLM
#include "interacttraj/llm/interpreter.h"
#include "interacttraj/llm/openai_client.h"
#endif

#ifndef ITRAJ_HAVE_LLM
namespace {

[[noreturn]] void no_llm(const char* what) {
  ITRAJ_FAIL(
      "%s needs the llm module, but this interpret was built without it (ITRAJ_WITH_LLM=OFF); only the "
      "offline interpreter is available (--llm offline). Rebuild with -DITRAJ_WITH_LLM=ON (libcurl)",
      what);
}

}  // namespace
#endif

int main(int argc, char** argv) {
  CLI::App app{
      "Turn an English traffic-scene description into the codes of the paper's prompt (map, vehicle and "
      "interaction codes), offline or through an OpenAI-compatible LLM."};
  app.name("interpret");
  std::string text, llm = "offline", fmt = "text", base_url, model;
  uint64_t seed = 0;
  itraj::codes::CodeOptions options;  // the code book's defaults (the paper's setup)
  bool no_examples = false, show_prompt = false, strict = false;
  app.add_option("--text", text, "the description, e.g. \"The ego overtakes a slow truck.\"");
  app.add_option("--llm", llm,
                 "offline (rule-based, no network; the default) or openai (an OpenAI-compatible "
                 "server from ITRAJ_LLM_BASE_URL / ITRAJ_LLM_MODEL / ITRAJ_LLM_API_KEY)")
      ->check(CLI::IsMember({"offline", "openai"}));
  app.add_option("--format", fmt, "text (the prompt's answer format plus findings and notes) or json")
      ->check(CLI::IsMember({"text", "json"}));
  app.add_option("--seed", seed, "seed of the values the text leaves open (offline)");
  app.add_option("--regions", options.num_regions, "number of regions around the ego (ablation: 4, 8)")
      ->capture_default_str();
  app.add_option("--distance-gap", options.interaction_distance_gap_m,
                 "interaction distance bin width in metres (ablation: 10, 20)")
      ->capture_default_str();
  app.add_option("--base-url", base_url, "--llm openai: the API root (overrides ITRAJ_LLM_BASE_URL)");
  app.add_option("--model", model, "--llm openai: the model name (overrides ITRAJ_LLM_MODEL)");
  app.add_flag("--strict", strict,
               "exit with status 3 when anything was not understood, could not be placed or breaks a rule of the "
               "prompt (the report is printed either way)");
  app.add_flag("--no-examples", no_examples, "--llm openai: send the prompt without its few-shot examples");
  app.add_flag("--show-prompt", show_prompt,
               "print the conversation --llm openai would send (system prompt, few-shot examples, the query) and "
               "exit; sends nothing");
  return itraj::apps::run(app, argc, argv, [&] {
    options.validate();
    if (show_prompt) {
#ifdef ITRAJ_HAVE_LLM
      for (const auto& m : itraj::llm::build_messages(text.empty() ? "<description>" : text, options, !no_examples)) {
        std::printf("===== %s =====\n%s\n", m.role.c_str(), m.content.c_str());
      }
      return 0;
#else
      no_llm("--show-prompt");
#endif
    }
    ITRAJ_CHECK(!text.empty(), "--text is required: the description to interpret, e.g. --text \"The ego turns left.\"");
    itraj::text::InterpretResult result;
    if (llm == "offline") {
      itraj::text::InterpretOptions io;
      io.seed = seed;
      result = itraj::text::interpret_offline(text, options, io);
    } else {
#ifdef ITRAJ_HAVE_LLM
      itraj::llm::OpenAiOptions lo = itraj::llm::OpenAiOptions::from_env();
      if (!base_url.empty()) lo.base_url = base_url;
      if (!model.empty()) lo.model = model;
      ITRAJ_CHECK(!lo.base_url.empty(),
                  "--llm openai needs an OpenAI-compatible server, but no base URL is configured: set "
                  "ITRAJ_LLM_BASE_URL (e.g. https://api.openai.com/v1 or http://127.0.0.1:8080/v1) or pass --base-url "
                  "(docs/llm.md)");
      ITRAJ_CHECK(!lo.model.empty(),
                  "--llm openai needs a model name, but none is configured: set ITRAJ_LLM_MODEL (e.g. gpt-4o) or pass "
                  "--model (docs/llm.md)");
      lo.on_retry = [](const std::string& m) { std::fprintf(stderr, "interpret: %s\n", m.c_str()); };
      itraj::llm::OpenAiClient client(lo);
      result = itraj::llm::interpret_with_llm(client, text, options, !no_examples);
#else
      no_llm("--llm openai");
#endif
    }
    const std::string out = fmt == "json" ? itraj::text::report_json(result) : itraj::text::report_text(result);
    std::printf("%s\n", out.c_str());
    if (strict && (!result.not_understood.empty() || !result.impossible.empty())) {
      std::fprintf(
          stderr,
          "interpret: --strict: %zu phrase(s) not understood or not placed, %zu impossible request(s) (see the "
          "report)\n",
          result.not_understood.size(), result.impossible.size());
      return 3;
    }
    return 0;
  });
}
