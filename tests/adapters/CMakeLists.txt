fovea_add_test(sim_tests SOURCES sim_test.cpp LIBS fovea::adapters)
fovea_add_test(pacer_tests SOURCES pacer_test.cpp LIBS fovea::adapters)
