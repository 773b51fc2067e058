project('cablab', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 0.63',
  default_options : ['c_std=c11', 'warning_level=2', 'buildtype=debugoptimized'])

cc = meson.get_compiler('c')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', '-D_DEFAULT_SOURCE', language : 'c')

m_dep = cc.find_library('m', required : false)
gsl_dep = dependency('gsl')
lua_dep = dependency('lua5.4')
curses_dep = dependency('ncursesw')

subdir('src/core')
subdir('src/lua')
subdir('src/tui')
subdir('src/app')
subdir('tests')
if get_option('fuzz')
  subdir('fuzz')
endif
