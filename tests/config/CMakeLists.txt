imc_test(imc_config_tests SOURCES config_test.cpp DEPS imc_config)
