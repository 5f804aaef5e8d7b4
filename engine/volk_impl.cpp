// volk's implementation, compiled from Debian's libvulkan-volk-dev header (not copied in).
#define VOLK_IMPLEMENTATION
#include <volk.h>
