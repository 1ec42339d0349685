// --fracture-format: the fracture list's format by name, for files whose extension does not
// say it (dfnWorks' polygon files are .dat, but so are other files).

#include "commands.h"
#include "dfnkit/io/fracture_list.h"

namespace dfnconvert {

void add_fracture_format_option(CLI::App& command, std::string& format) {
  command
      .add_option("--fracture-format", format,
                  "Format of --fractures whatever its extension: json, csv, geo or dfnworks (dfnWorks' polygons.dat; "
                  "default: from the extension, .dat = dfnworks)")
      ->check(CLI::IsMember({"json", "csv", "geo", "dfnworks"}));
}

dfn::io::FractureList read_fracture_option(const std::string& path, const std::string& format,
                                           const dfn::io::FractureReadOptions& options) {
  if (format.empty()) return dfn::io::read_fractures(path, options);
  return dfn::io::read_fractures(path, *dfn::io::parse_fracture_format(format), options);  // checked by the option
}

}  // namespace dfnconvert
