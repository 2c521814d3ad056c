# imc_config: the configuration as plain values, and its TOML reader (toml++ stays inside).
imc_glob(config_sources ${CMAKE_CURRENT_SOURCE_DIR})
imc_library(imc_config SOURCES ${config_sources} PUBLIC_DEPS imc_base PRIVATE_DEPS imc::tomlplusplus)
