# libprism3d_ui (studio): arrives with the studio issue. Nothing is built here yet.
