# The renderer's tests decode the PNG / GIF bytes back with libgd.
itraj_add_test(viz DEPS interacttraj::viz PkgConfig::GD)
