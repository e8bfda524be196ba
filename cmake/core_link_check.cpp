// The executable of phongcl_core_link_check (CMakeLists.txt): nothing to run. It exists to link every object of
// phongcl_core on its own, so that a call from the core into phongcl_tools is an undefined reference at build time.
int main() { return 0; }
