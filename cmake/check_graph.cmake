# The target graph against the layer table (docs/architecture.md §2):
#
#   cmake -DSOURCE=<tree> -DWORK=<dir> [-DGENERATOR=Ninja] [-DOPTIONS=a;b;...] -P check_graph.cmake
#       configures <tree> in <dir> with OPTIONS (the main build's), writing
#       `cmake --graphviz` and the configure's target -> layer map, then checks them;
#   cmake -DDOT=<file.dot> -DLAYERS=<map.txt> -P check_graph.cmake
#       checks an existing graph (tests/layering/graph/ proves the check fails).
#
# Every edge between two of our targets must go down: the target it depends on must be
# in its own layer or that layer's closure (cmake/layers.cmake; a test binary of
# tests/<folder>/ stands on <folder>). And no target may reach itself (a cycle).
# Edges to external targets (Boost, GL, the imc_dep_* wrappers) are not checked.
# Exits with FATAL_ERROR listing every problem; the last line is the summary.
cmake_minimum_required(VERSION 3.20)
include(${CMAKE_CURRENT_LIST_DIR}/layers.cmake)

if(NOT DOT)
  if(NOT SOURCE OR NOT WORK)
    message(FATAL_ERROR "usage: cmake -DSOURCE=<tree> -DWORK=<dir> [-DOPTIONS=...] -P check_graph.cmake")
  endif()
  if(NOT GENERATOR)
    set(GENERATOR Ninja)
  endif()
  file(REMOVE_RECURSE ${WORK})
  file(MAKE_DIRECTORY ${WORK})
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/build -G ${GENERATOR} ${OPTIONS}
                          --graphviz=${WORK}/graph/imc.dot
                  RESULT_VARIABLE configured OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT configured EQUAL 0)
    message(FATAL_ERROR "layer graph: the configure failed:\n${out}\n${err}")
  endif()
  set(DOT ${WORK}/graph/imc.dot)
  set(LAYERS ${WORK}/build/imc_layers.txt)
endif()

# target -> layer, one "name layer" per line (written by the configure, ImcTargets.cmake).
file(STRINGS ${LAYERS} layer_lines)
set(ours "")
foreach(line ${layer_lines})
  if(line MATCHES "^([^ ]+) (.+)$")
    set(layer_of_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
    list(APPEND ours ${CMAKE_MATCH_1})
  endif()
endforeach()

# Nodes and edges of the dot file.
file(STRINGS ${DOT} dot_lines)
set(edges "")
foreach(line ${dot_lines})
  if(line MATCHES "^[ \t]*\"(node[0-9]+)\"[ \t]*\\[[ \t]*label[ \t]*=[ \t]*\"([^\"]*)\"")
    set(name_of_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
  elseif(line MATCHES "^[ \t]*\"(node[0-9]+)\"[ \t]*->[ \t]*\"(node[0-9]+)\"")
    list(APPEND edges "${CMAKE_MATCH_1}>${CMAKE_MATCH_2}")
  endif()
endforeach()

set(problems "")
set(internal 0)
foreach(edge ${edges})
  string(REPLACE ">" ";" pair "${edge}")
  list(GET pair 0 from_node)
  list(GET pair 1 to_node)
  set(from "${name_of_${from_node}}")
  set(to "${name_of_${to_node}}")
  if(NOT from IN_LIST ours OR NOT to IN_LIST ours)
    continue()
  endif()
  if(to IN_LIST deps_of_${from})
    continue()  # graphviz may repeat an edge (PUBLIC and PRIVATE parts)
  endif()
  list(APPEND deps_of_${from} ${to})
  math(EXPR internal "${internal} + 1")
  set(from_layer ${layer_of_${from}})
  set(base_layer ${from_layer})
  set(is_test OFF)
  if(NOT from_layer MATCHES "^tests/(support|e2e|lab)$" AND from_layer MATCHES "^tests/(.+)$")
    set(base_layer ${CMAKE_MATCH_1})  # a test binary stands on the folder it tests
    set(is_test ON)
  endif()
  set(allowed ${base_layer} ${IMC_LAYER_CLOSURE_${base_layer}})
  if(is_test AND layer_of_${to} IN_LIST IMC_PROGRAM_LAYERS)
    continue()  # a test that runs a program as a process is built after it
  endif()
  if(NOT layer_of_${to} IN_LIST allowed)
    list(APPEND problems "${from} (${from_layer}/) depends on ${to} (${layer_of_${to}}/), which is not below it")
  endif()
endforeach()

# Cycles: a depth-first search from every target; reaching a target on the current path.
function(imc_graph_visit node path)
  list(FIND path ${node} at)
  if(at GREATER -1)
    list(SUBLIST path ${at} -1 loop)
    list(APPEND loop ${node})
    string(REPLACE ";" " -> " text "${loop}")
    set_property(GLOBAL APPEND PROPERTY IMC_GRAPH_CYCLES "cycle: ${text}")
    return()
  endif()
  get_property(done GLOBAL PROPERTY IMC_GRAPH_DONE)
  if(node IN_LIST done)
    return()
  endif()
  list(APPEND path ${node})
  foreach(next ${deps_of_${node}})
    imc_graph_visit(${next} "${path}")
  endforeach()
  set_property(GLOBAL APPEND PROPERTY IMC_GRAPH_DONE ${node})
endfunction()
foreach(target ${ours})
  imc_graph_visit(${target} "")
endforeach()
get_property(cycles GLOBAL PROPERTY IMC_GRAPH_CYCLES)
list(APPEND problems ${cycles})

list(LENGTH ours n_targets)
list(LENGTH problems n_problems)
set(summary "layer graph: ${n_targets} targets, ${internal} internal edges, ${n_problems} problems")
if(problems)
  string(REPLACE ";" "\n  " text "${problems}")
  message(FATAL_ERROR "${summary}:\n  ${text}")
endif()
message(STATUS "${summary}")
