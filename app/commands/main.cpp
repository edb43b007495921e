#include "Cli.h"

int main(int argc, char **argv) { return primservo::runCli(argc, argv); }
