project('cablab', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 0.63',
  default_options : ['c_std=c11', 'warning_level=2', 'buildtype=debugoptimized'])

cc = meson.get_compiler('c')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', '-D_DEFAULT_SOURCE', language : 'c')
# The version is written once, above; every part that prints it takes it from here.
add_project_arguments('-DCABLAB_VERSION="' + meson.project_version() + '"', language : 'c')
# No fused multiply-adds behind the code's back: results then do not depend
# on the CPU or on -march (a Lua controller and its C twin agree to the bit).
add_project_arguments(cc.get_supported_arguments('-ffp-contract=off'), language : 'c')
# x86-64-v3 (AVX2) where the building CPU has it: the QP's kernels run a
# quarter faster.  -march=native also builds and passes, but GCC 12.2 with
# AVX-512 code generation miscompiles an automatic double[4] = {1, 1, 1, 0}
# copied by memcpy into a broadcast of 1.0 (tests/test_qp.c works around it
# with a static table); x86-64-v3 keeps results off that code generator.
v3_check = '''
#if !(defined(__AVX2__) && defined(__FMA__) && defined(__BMI2__) && defined(__F16C__) && defined(__LZCNT__) && defined(__MOVBE__))
#error no x86-64-v3
#endif
'''
if get_option('native') and cc.compiles(v3_check, args : '-march=native', name : 'CPU has x86-64-v3')
  add_project_arguments('-march=x86-64-v3', language : 'c')
endif

m_dep = cc.find_library('m', required : false)
gsl_dep = dependency('gsl')
lua_dep = dependency('lua5.4')
seccomp_dep = dependency('libseccomp')
curses_dep = dependency('ncursesw')
threads_dep = dependency('threads')

# The layers, each a static library that may include only the layers named
# before it (an arrow A <- B: B includes A):
#   io      file formats and streams; knows no truck
#   core    the physics, roads, controllers, metrics; includes nothing above
#   lua <- core                 scenarios, the cablab module, Lua controllers
#   study <- core, io, lua      the engines: sweep, merge, validation, report,
#                               plot, output
#   tui <- core, io, lua        the live workbench
#   app <- all of them          the commands: options, usage, writers
# io and core stand side by side: neither includes the other.
subdir('src/io')
subdir('src/core')
subdir('src/lua')
subdir('src/study')
subdir('src/tui')
subdir('src/app')
# What an installed cablab finds beside it (the data dir of src/lua), and
# its man page.
foreach d : ['scenarios', 'plugins', 'lua']
  install_subdir(d, install_dir : cablab_datadir)
endforeach
# the lab handouts, where `cablab lab N` says they are
install_subdir('docs/labs', install_dir : cablab_datadir / 'docs')
install_man('docs/cablab.1')
subdir('tests')
if get_option('fuzz')
  subdir('fuzz')
endif
