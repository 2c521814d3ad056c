# imc_app: program scaffolding (CLI11 options, spdlog set-up). Programs only.
if(IMC_HAVE_SPDLOG)
  imc_library(imc_app SOURCES program.cpp DEPS imc_config imc::cli11 spdlog::spdlog)
  target_compile_definitions(imc_app PRIVATE
    IMC_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/default.toml")
endif()
