/* tui_dev.c -- `cablab tui` on its own, for development and the TUI tests. */
#include "tui.h"

int main(int argc, char **argv)
{
    argv[0] = "tui";
    return tui_main(argc, argv);
}
