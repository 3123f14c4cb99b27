# Developer commands (not part of the deployed service).
add_subdirectory(clip_picture)
add_subdirectory(clip_to_bvh)
add_subdirectory(motion_eval)
