// A runtime room reaching up into the offline layer: the layer check must refuse it.
#include "data/windows.h"
