"""The plugin machinery: hook specifications, the plugin manager, typed registries, component lookup, defaults,
and the protocols every kind of component implements."""
