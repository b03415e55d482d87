/* Everything ipopt-sys binds: Ipopt's C interface and its version macros. */
#include <IpStdCInterface.h>
#include <IpoptConfig.h>
