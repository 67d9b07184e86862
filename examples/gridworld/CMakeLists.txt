# The gridworld example plugin, built in tree with the same helper an installed package offers.
betty_add_plugin(gridworld gridworld_plugin.cc)
