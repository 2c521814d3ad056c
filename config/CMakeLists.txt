# imc_config: the configuration as plain values, and its TOML reader.
imc_library(imc_config SOURCES config_file.cpp DEPS imc_base imc::tomlplusplus)
