#include <cstdio>
int main() { std::puts("safeset"); return 0; }
