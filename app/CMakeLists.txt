# imc_app: program scaffolding (CLI11 options, spdlog set-up, --config). Programs only.
if(IMC_HAVE_SPDLOG)
  imc_glob(app_sources ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_app SOURCES ${app_sources} PUBLIC_DEPS imc_config imc::cli11
              PRIVATE_DEPS spdlog::spdlog)
  target_compile_definitions(imc_app PRIVATE
    IMC_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/default.toml")
endif()
