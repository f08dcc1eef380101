#include "interacttraj/llm/client.h"

namespace itraj::llm {

LlmClient::~LlmClient() = default;

}  // namespace itraj::llm
