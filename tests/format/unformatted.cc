// A file that .clang-format would change: scripts/format --check must reject it.
int  answer( ) {return 42;}
