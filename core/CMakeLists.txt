# core/: the motion system in plain C++ (no gRPC). One target per folder;
# dependencies point down: base <- geometry <- scene <- nav; furniture uses scene.
add_subdirectory(base)
add_subdirectory(geometry)
add_subdirectory(scene)
add_subdirectory(nav)
add_subdirectory(furniture)
add_subdirectory(skeleton)
add_subdirectory(clip)
add_subdirectory(bvh)
add_subdirectory(clip_picture)
add_subdirectory(nn)
add_subdirectory(model)
add_subdirectory(motion)
