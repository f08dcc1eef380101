// LLM answers in the prompt's fixed format, shared by the tests of the answer parser (text) and
// of the LLM path (llm).
#pragma once

namespace itraj::test {

// A valid answer: the ego changes lanes to the left on 2 one-way lanes and passes V2.
inline constexpr const char* kGoodAnswer =
    "Summary: two vehicles.\n"
    "Explanation: the ego overtakes V2.\n"
    "Vehicle Code:\n"
    "- 'V1': [-1, 0, 0, 4, 4, 5, 5, 6, 6, 4]\n"
    "- 'V2': [0, 0, 0, 2, 2, 2, 2, 2, 2, 1]\n"
    "Map Code:\n"
    "- 'Map': [2, 0, 0, 0, -1, 1]\n"
    "Interaction Code:\n"
    "- 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n"
    "- 'I2': [0, 0, 0, 0, 0] | [0, 0, 1, 2, 2]\n";

}  // namespace itraj::test
