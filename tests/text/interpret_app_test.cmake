# Smoke test of build/bin/interpret (run by ctest as text.interpret_app): exit codes and output.
#   cmake -DEXE=path/to/interpret -DWITH_LLM=ON|OFF -P interpret_app_test.cmake
# WITH_LLM: whether the app was built with the llm module (--llm openai, --show-prompt).
function(run_case name expected_rc pattern)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=ITRAJ_LLM_BASE_URL --unset=OPENAI_BASE_URL
                          --unset=ITRAJ_LLM_MODEL ${EXE} ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc)
    message(FATAL_ERROR "${name}: expected exit status ${expected_rc}, found ${rc}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  if(NOT "${out}${err}" MATCHES "${pattern}")
    message(FATAL_ERROR "${name}: output does not match '${pattern}'\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  message(STATUS "${name}: ok")
endfunction()

run_case(offline_text 0 "Vehicle Code:.*'V2': \\[0, .*Map Code:.*Interaction Code:.*Findings:.*Not understood:"
         --text "The ego overtakes a slow truck on a two-lane one-way road." --seed 3)
run_case(offline_json 0 "\"codes\": {\"map_code\": \\[2, 0, 0, 0, -1, 1\\]"
         --text "The ego overtakes a slow truck on a two-lane one-way road." --format json)
run_case(ablation_options 0 "'V2': \\[(6|7), "
         --text "A motorcycle rides on the left of the ego." --regions 8 --distance-gap 10)
run_case(not_understood 0 "Not understood:\n  \\* honks"
         --text "The ego honks at the slow car ahead.")
# --strict: 0 when everything was understood, 3 (report still printed) when something was not or a
# rule is broken.
run_case(strict_clean 0 "Not understood:\n  \\(none\\)"
         --text "The ego overtakes a slow truck on a two-lane one-way road." --strict)
run_case(strict_not_understood 3 "Not understood:\n  \\* honks.*--strict: 1 phrase"
         --text "The ego honks at the slow car ahead." --strict)
run_case(strict_impossible 3 "Impossible:\n  \\* V1: .*lane_change_left_from_leftmost_lane"
         --text "The ego drives in the leftmost lane of a two-lane one-way road and changes lanes to the left." --strict)
run_case(not_strict_impossible 0 "Impossible:\n  \\* V1: .*lane_change_left_from_leftmost_lane"
         --text "The ego drives in the leftmost lane of a two-lane one-way road and changes lanes to the left.")
run_case(missing_text 2 "--text is required" --format json)
run_case(bad_flag 1 "" --text "x" --llm gpt)
if(WITH_LLM)
  run_case(openai_without_base_url 2 "no base URL is configured"
           --text "The ego turns left." --llm openai)
  run_case(show_prompt 0 "===== system =====.*Query: The ego turns left"
           --show-prompt --text "The ego turns left.")
else()
  run_case(openai_without_llm_module 2 "--llm openai needs the llm module, but this interpret was built without it"
           --text "The ego turns left." --llm openai)
  run_case(show_prompt_without_llm_module 2 "--show-prompt needs the llm module"
           --show-prompt --text "The ego turns left.")
endif()
