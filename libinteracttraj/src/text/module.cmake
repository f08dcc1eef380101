# Text -> codes: the interaction-aware prompt (generated from codes::CodeOptions), the offline
# rule-based interpreter (the default; no network) and the LLM path through llm::LlmClient.
itraj_add_module(text DEPS interacttraj::codes interacttraj::llm PRIVATE_DEPS nlohmann_json::nlohmann_json)
