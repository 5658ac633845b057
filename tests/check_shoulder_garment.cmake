# `shoulder --garment` puts each garment on the sample's arm: the repo's
# curved grid (no skin: the fit transform), the sample's sleeve.gltf (its
# upper_arm joint on the shoulder) and a metre-scale copy of it, written here
# (a root node scaling the whole scene by 1/16, so its mesh and skeleton are
# 0.275 m along the upper arm, as a real garment in metres is). Each run must
# exit 0 with no upload or draw error, put the garment's box centre within
# two arm radii of the upper arm's axis at rest and over the motion, and
# give it an arm's size (its largest side 2 to 9 units: not a speck by the
# neck, not a tent); the metre copy must land where the sleeve does. The
# folded grid (no skin, thinner than the arm: laid on its front and bent
# round it) must lie on the arm: no control point further than one arm
# radius off its surface (laid flat, 3.43 wide, its corners stood 1.28 off
# it, a card across the raised arm).
# Inputs: SHOULDER (the executable), SOURCE_DIR (the repository), OUT (a folder).
cmake_minimum_required(VERSION 3.19) # string(JSON)
set(arm_reach 1.44) # two of the upper arm's radius (0.72)

file(READ "${SOURCE_DIR}/samples/shoulder/sleeve.gltf" gltf)
string(JSON roots GET "${gltf}" scenes 0 nodes)
string(JSON node_count LENGTH "${gltf}" nodes)
string(JSON gltf SET "${gltf}" nodes ${node_count} "{\"name\": \"metres\", \"scale\": [0.0625, 0.0625, 0.0625], \"children\": ${roots}}")
string(JSON gltf SET "${gltf}" scenes 0 nodes "[${node_count}]")
file(MAKE_DIRECTORY "${OUT}")
file(WRITE "${OUT}/sleeve_in_metres.gltf" "${gltf}")

function(run_garment name file result_box)
  execute_process(COMMAND ${SHOULDER} --frames 6 --size 160x100 --garment ${file} --out ${OUT}/${name}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR err MATCHES "upload|draw:")
    message(FATAL_ERROR "shoulder --garment ${file} exited ${rc}:\n${out}\n${err}")
  endif()
  set(number "(-?[0-9]+\\.[0-9]+)")
  set(point "\\([-0-9., ]+\\)")
  if(NOT out MATCHES "placed on the arm: bounding box (${point} to ${point}), size ${number} x ${number} x ${number}; centre ${number} from")
    message(FATAL_ERROR "shoulder --garment ${file} printed no placement line:\n${out}")
  endif()
  set(box "${CMAKE_MATCH_1}")
  set(largest ${CMAKE_MATCH_2})
  foreach(side ${CMAKE_MATCH_3} ${CMAKE_MATCH_4})
    if(side GREATER largest)
      set(largest ${side})
    endif()
  endforeach()
  set(centre ${CMAKE_MATCH_5})
  if(centre GREATER arm_reach OR largest LESS 2.0 OR largest GREATER 9.0)
    message(FATAL_ERROR "${name} is not on the arm at rest: its centre ${centre} from the upper arm's axis (at most "
                        "${arm_reach}), its largest side ${largest} (2 to 9)")
  endif()
  if(NOT out MATCHES "over the motion: the garment's centre at most ${number} from the upper arm's axis")
    message(FATAL_ERROR "shoulder --garment ${file} printed no distance over the motion:\n${out}")
  endif()
  if(CMAKE_MATCH_1 GREATER arm_reach)
    message(FATAL_ERROR "${name} leaves the arm during the motion: its centre ${CMAKE_MATCH_1} from the upper arm's axis")
  endif()
  if(NOT out MATCHES "from its surface, farthest ${number} \\(radius ${number}\\)")
    message(FATAL_ERROR "shoulder --garment ${file} printed no farthest control point:\n${out}")
  endif()
  message(STATUS "${name}: box ${box}, largest side ${largest}, centre ${centre} from the arm's axis, farthest control "
                 "point ${CMAKE_MATCH_1} off its surface")
  set(${result_box} "${box}" PARENT_SCOPE)
  set(${name}_farthest ${CMAKE_MATCH_1} PARENT_SCOPE)
  set(${name}_radius ${CMAKE_MATCH_2} PARENT_SCOPE)
endfunction()

run_garment(curved_grid "${SOURCE_DIR}/tests/data/curved_grid.gltf" grid_box)
run_garment(folded_grid "${SOURCE_DIR}/tests/data/folded_grid.gltf" folded_grid_box)
if(folded_grid_farthest GREATER folded_grid_radius)
  message(FATAL_ERROR "the folded grid stands off the arm: a control point ${folded_grid_farthest} off its surface "
                      "(at most one arm radius, ${folded_grid_radius})")
endif()
run_garment(sleeve "${SOURCE_DIR}/samples/shoulder/sleeve.gltf" sleeve_box)
run_garment(sleeve_in_metres "${OUT}/sleeve_in_metres.gltf" metres_box)
if(NOT metres_box STREQUAL sleeve_box)
  message(FATAL_ERROR "the metre-scale sleeve lands at ${metres_box}, the sleeve at ${sleeve_box}")
endif()
