# `shoulder --garment` wears every glTF fixture of tests/data/ (docs/gltf.md#fixtures)
# over a raise 0 -> 90 -> 180 -> 90 -> 0 (five frames), each built the
# sample's default way (the limit surface where OpenSubdiv is built in). Each
# run must exit 0 with no upload or draw error, and over the motion keep:
#   - G1 under 0.01 degrees on every shared edge (the issue's bound);
#   - the area within 1% of rest (the issue's bound for the skinned sleeve);
#   - no surface sample inside the body (worst penetration 0.5% of a
#     capsule's radius at most, the fold-on-a-body issue's bound);
#   - the garment on the arm at rest: its nearest control point outside the
#     arm's surface (not threaded through it), its box centre within three
#     arm radii of the upper arm's axis (a closed garment is laid against the
#     arm's front) and its largest side 1.5 to 10 units (not a speck, not a
#     balloon: the sphere once came out 44 across).
# The painted sleeves must fold by their file's driver (the "fold: the file's
# driver" line) and show it: at the highest raise (180 degrees) a layered
# share above 0 (docs/fold.md#layered-share). fold_sleeve.gltf only with the
# limit surface (LIMIT_BUILD on): through its vertices its patches
# are twice as long, and the fold's reach (0.245 placed) is shorter than a
# seam vertex's distance to its crossing point, so nothing within it moves
# (docs/fold.md#fold-reach). fold_sleeve_taper.gltf and fold_sleeve_quads.gltf
# paint their ring from 1 on top to 0.4 underneath: the fold line must name those weights (a third
# argument, the lightest painted weight), so the paint reaches the placed
# garment's fold (the placement moves the patches, and make_network_fold
# finds each weight by its position).
# Inputs: SHOULDER (the executable), DATA_DIR (tests/data), OUT (a folder),
# LIMIT_BUILD (ON when the sample's default build is the limit surface).
cmake_minimum_required(VERSION 3.19)
set(max_g1 0.01)
set(max_drift 1.0)
set(max_penetration 0.5)
set(arm_reach 2.16) # three of the upper arm's radius (0.72)

set(number "(-?[0-9]+\\.[0-9]+)")
function(expect_at_most name what value bound)
  if(value GREATER bound)
    message(FATAL_ERROR "${name}: ${what} ${value}, over the bound ${bound}")
  endif()
endfunction()

function(run_fixture name folds)
  execute_process(COMMAND ${SHOULDER} --frames 5 --size 160x100 --garment ${DATA_DIR}/${name}.gltf --out ${OUT}/${name}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR err MATCHES "upload|draw:")
    message(FATAL_ERROR "shoulder --garment ${name}.gltf exited ${rc}:\n${out}\n${err}")
  endif()
  if(NOT out MATCHES "over the motion: max G1 error ${number} deg, max \\|area drift\\| ${number}%")
    message(FATAL_ERROR "${name}: no G1 and area line:\n${out}")
  endif()
  set(g1 ${CMAKE_MATCH_1})
  set(drift ${CMAKE_MATCH_2})
  expect_at_most(${name} "max G1 error (deg)" ${g1} ${max_g1})
  expect_at_most(${name} "max |area drift| (%)" ${drift} ${max_drift})
  if(NOT out MATCHES "worst penetration ${number}% of a capsule's radius")
    message(FATAL_ERROR "${name}: no penetration line:\n${out}")
  endif()
  set(penetration ${CMAKE_MATCH_1})
  expect_at_most(${name} "worst penetration (% of a radius)" ${penetration} ${max_penetration})
  if(NOT out MATCHES "size ${number} x ${number} x ${number}; centre ${number} from the upper arm's axis, nearest control point ${number} from its surface")
    message(FATAL_ERROR "${name}: no placement line:\n${out}")
  endif()
  set(largest ${CMAKE_MATCH_1})
  foreach(side ${CMAKE_MATCH_2} ${CMAKE_MATCH_3})
    if(side GREATER largest)
      set(largest ${side})
    endif()
  endforeach()
  set(centre ${CMAKE_MATCH_4})
  set(nearest ${CMAKE_MATCH_5})
  expect_at_most(${name} "box centre's distance from the upper arm's axis" ${centre} ${arm_reach})
  expect_at_most(${name} "largest side" ${largest} 10.0)
  if(largest LESS 1.5 OR nearest LESS 0.0)
    message(FATAL_ERROR "${name}: largest side ${largest} (at least 1.5), nearest control point ${nearest} from the arm's "
                        "surface (inside when negative)")
  endif()
  set(fold_text "no fold seam")
  if(folds)
    if(NOT out MATCHES "fold: the file's driver")
      message(FATAL_ERROR "${name}: the file's fold driver is not used:\n${out}")
    endif()
    if(NOT out MATCHES "at the highest raise \\(${number} deg\\) overhang ${number}, layered share ${number}")
      message(FATAL_ERROR "${name}: no fold line:\n${out}")
    endif()
    set(fold_text "at ${CMAKE_MATCH_1} deg overhang ${CMAKE_MATCH_2}, layered share ${CMAKE_MATCH_3}")
    if(NOT CMAKE_MATCH_1 EQUAL 180.0 OR NOT CMAKE_MATCH_3 GREATER 0.0)
      message(FATAL_ERROR "${name}: no fold at the top of the raise: ${fold_text}")
    endif()
    if(ARGC GREATER 2)
      if(NOT out MATCHES "fold weights ([0-9.]+) to ([0-9.]+),")
        message(FATAL_ERROR "${name}: no fold weights in the fold line:\n${out}")
      endif()
      if(NOT CMAKE_MATCH_1 EQUAL ${ARGV2} OR NOT CMAKE_MATCH_2 EQUAL 1)
        message(FATAL_ERROR "${name}: the fold's weights run ${CMAKE_MATCH_1} to ${CMAKE_MATCH_2}, not the painted ${ARGV2} to 1")
      endif()
      string(APPEND fold_text ", weights ${CMAKE_MATCH_1} to ${CMAKE_MATCH_2}")
    endif()
  endif()
  message(STATUS "${name}: G1 ${g1} deg, area drift ${drift}%, penetration ${penetration}%, at rest centre ${centre} "
                 "from the arm's axis, nearest point ${nearest} off the arm, largest side ${largest}; ${fold_text}")
endfunction()

run_fixture(tube OFF)
run_fixture(skinned_sleeve OFF)
run_fixture(folded_grid OFF)
run_fixture(uv_sphere OFF)
run_fixture(fold_sleeve ${LIMIT_BUILD})
run_fixture(fold_sleeve_quads ON 0.4)
run_fixture(fold_sleeve_taper ON 0.4)
