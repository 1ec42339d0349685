#include "dfnkit/kernel/point.h"
