# The network lab (tests/lab/lab.sh, issue 16): the real programs on ten network
# namespaces joined by a bridge. Skipped (exit 77) where namespaces cannot be made.
# The fault proxy (imc-faultproxy) and the unit tests of its schedule.
if(TARGET imc_base AND IMC_HAVE_BOOST)
  imc_program(imc-faultproxy SOURCES fault_proxy_main.cpp fault_schedule.cpp DEPS imc_base Boost::boost
              Threads::Threads)
  set_target_properties(imc-faultproxy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  imc_test(imc_lab_tests SOURCES fault_schedule_test.cpp fault_schedule.cpp DEPS imc_base)
endif()

if(TARGET imc-master AND TARGET imc-replica AND TARGET imc-tracksim AND TARGET imc-e2e-logcheck
   AND TARGET imc-faultproxy)
  # The short faults run by default (~90 s together); IMC_LAB_LONG=ON adds the 10 s
  # partition, the tracking server gone for 5 s, unicast sync, the tc tbf rate and the
  # 320k-face resync over 1 Gbit/s and 100 Mbit/s (LAB_FACES, LAB_RESYNC_RATES).
  option(IMC_LAB_LONG "the network lab's longer variants too (unicast sync, tc tbf rate)" OFF)
  set(lab_scenarios multicast kill stop loss garbage key)
  if(IMC_LAB_LONG)
    list(APPEND lab_scenarios link tracking unicast rate resync)
  endif()
  foreach(scenario ${lab_scenarios})
    add_test(NAME lab_${scenario}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lab.sh ${scenario} $<TARGET_FILE_DIR:imc-master>
                     $<TARGET_FILE:imc-e2e-logcheck> $<TARGET_FILE:imc-faultproxy>)
    # Ten hosts' worth of processes each: one lab at a time.
    set_tests_properties(lab_${scenario} PROPERTIES LABELS "e2e;lab" TIMEOUT 120 SKIP_RETURN_CODE 77
                         RUN_SERIAL TRUE)
  endforeach()
endif()
