# File and stream I/O shared by the program and the TUI: the JSON writer
# and reader, the CSV reader, atomic file writes, file watches and the
# progress line of long commands.  Below the core in
# the layering: it knows nothing of trucks, and the core does not use it.
io_src = files(
  'afile.c',
  'csv.c',
  'json.c',
  'jsonread.c',
  'progress.c',
  'watch.c',
)

io_lib = static_library('cablab_io', io_src,
  dependencies : [m_dep])
io_dep = declare_dependency(link_with : io_lib,
  include_directories : include_directories('.'),
  dependencies : [m_dep])
