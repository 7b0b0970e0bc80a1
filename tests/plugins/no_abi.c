/* A plug-in that does not say which ABI it was built for (no
 * GDR_PLUGIN_ABI_EXPORT; tests/test_strategy.py): gdr must refuse it. */
#include "gdr.h"

const struct gdr_strategy *gdr_plugin_strategy(const char *argument)
{
    (void)argument;
    return NULL;
}
