// A shared library that exports a function, but not cairn's entry point.
extern "C" __attribute__((visibility("default"))) int not_a_cairn_plugin() { return 42; }
