itraj_add_test(eval DEPS interacttraj::eval itraj_test_synth nlohmann_json::nlohmann_json)
# The app test runs build/bin/evaluate: build it first.
if(TARGET eval_test AND TARGET evaluate)
  add_dependencies(eval_test evaluate)
endif()
