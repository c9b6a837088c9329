# Fuzz targets of semloc's parsers of outside input (docs/RESULTS.md, "Issue 19").
#
# Each fuzz/targets/<name>.cpp defines LLVMFuzzerTestOneInput; fuzz/corpus/<name>/ is its seed
# corpus. In every build (gcc included) each target is linked with smoke_driver.cpp into
# fuzz_smoke_<name>, run by CTest (label fuzz-smoke) over its corpus and a few thousand
# deterministic mutations. With -DSEMLOC_FUZZ=ON (clang, scripts/dev fuzz) each target is also
# linked with libFuzzer into fuzz_<name>.
option(SEMLOC_FUZZ "Build the libFuzzer binaries fuzz_<target> (clang only)" OFF)
set(SEMLOC_FUZZ_SMOKE_MUTATIONS 3000 CACHE STRING "Mutated inputs per target in fuzz-smoke")

file(GLOB SEMLOC_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/targets/*.cpp)

# Each target links only the layer of its parser (the fuzz build compiles no more than that):
# io (with camera, semantic, features below it), map for map_* targets, which also seal payloads
# in the protobuf envelope and so see the generated schema, or detection for model_card_json.
function(semloc_fuzz_links target layer)
  target_link_libraries(${target} PRIVATE semloc_${layer} semloc_warnings protobuf::libprotobuf)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(${target} SYSTEM PRIVATE ${CMAKE_BINARY_DIR}/src/semloc/proto)
  add_dependencies(${target} semloc_proto)
endfunction()

add_executable(fuzz_make_seeds make_seeds.cpp)
semloc_fuzz_links(fuzz_make_seeds map)

foreach(source ${SEMLOC_FUZZ_TARGETS})
  get_filename_component(name ${source} NAME_WE)
  set(layer io)
  if(name MATCHES "^map_")
    set(layer map)
  elseif(name MATCHES "^model_card")
    set(layer detection)
  endif()
  add_executable(fuzz_smoke_${name} ${source} smoke_driver.cpp)
  semloc_fuzz_links(fuzz_smoke_${name} ${layer})
  add_test(NAME fuzz_smoke.${name}
           COMMAND fuzz_smoke_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   ${SEMLOC_FUZZ_SMOKE_MUTATIONS} 19)
  semloc_timeout(semloc_t 300)
  set_tests_properties(fuzz_smoke.${name} PROPERTIES LABELS fuzz-smoke TIMEOUT ${semloc_t})
  if(SEMLOC_FUZZ)
    add_executable(fuzz_${name} ${source})
    semloc_fuzz_links(fuzz_${name} ${layer})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
