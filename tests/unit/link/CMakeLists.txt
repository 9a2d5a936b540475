# The space link without a network (vdr_link): presets, parsing and its errors, the QoS tiers,
# the environment fallbacks and the LinkModel on a simulated clock.
vdr_add_unit_test(link_config_test SOURCES link_config_test.cpp LIBS vdr_link)
