// `granflow dem FILE.prm`: a DEM run of the split-bottom cell (or a periodic box).
#include "app/commands.h"

namespace granflow::app
{
void add_dem_commands(CLI::App &app)
{
  app.add_subcommand("dem", "DEM simulation (not yet available)");
}
} // namespace granflow::app
