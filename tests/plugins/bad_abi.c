/* A plug-in built for another plug-in ABI (tests/test_strategy.py): gdr
 * must refuse it before calling anything in it. */
#include "gdr.h"

const int gdr_plugin_abi = GDR_PLUGIN_ABI + 1;

const struct gdr_strategy *gdr_plugin_strategy(const char *argument)
{
    (void)argument;
    return NULL;
}
