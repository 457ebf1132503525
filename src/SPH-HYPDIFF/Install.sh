# Install/unInstall package files in LAMMPS
# mode = 0/1/2 for uninstall/install/update
#
# SPH-HYPDIFF: all *.cpp and *.h files of this folder are package files
# (globbed, not listed, so new styles and helpers need no edit here).
# The package needs the Eigen3 headers.  On install, a token
#   $(sph_hypdiff_SYSINC)
# is added to the PKG_SYSINC line of ../Makefile.package and the line
#   sph_hypdiff_SYSINC = <EIGEN_INC>
# is added to ../Makefile.package.settings.  EIGEN_INC defaults to
# -I/usr/include/eigen3 and can be overridden from the environment or the
# make command line, e.g.
#   make yes-sph-hypdiff EIGEN_INC=-I/opt/eigen-3.4
# Uninstall removes exactly that token and that line again.

mode=$1

# enforce using portable C locale
LC_ALL=C
export LC_ALL

case "$mode" in
  0|1|2) ;;
  *) echo "Usage: sh Install.sh 0|1|2  (uninstall/install/update)" >&2
     exit 1 ;;
esac

# LAMMPS runs this as "cd SPH-HYPDIFF; sh Install.sh N"; also work when
# called by path from elsewhere
cd "$(dirname "$0")" || exit 1

# arg1 = file, arg2 = file it depends on

action () {
  if (test $mode = 0) then
    rm -f ../$1
  elif (! cmp -s $1 ../$1) then
    if (test -z "$2" || test -e ../$2) then
      cp $1 ..
      if (test $mode = 2) then
        echo "  updating src/$1"
      fi
    fi
  elif (test -n "$2") then
    if (test ! -e ../$2) then
      rm -f ../$1
    fi
  fi
}

# all package files with no dependencies (globbed; the list grows)

for file in *.cpp *.h; do
  test -f ${file} && action ${file}
done

# edit 2 Makefile.package files to include/exclude package info

if (test $mode = 1) then

  if (test -z "$EIGEN_INC") then
    EIGEN_INC=-I/usr/include/eigen3
  fi

  # warn (do not fail) when no -I directory of EIGEN_INC holds Eigen/Core
  found=0
  for flag in $EIGEN_INC; do
    case "$flag" in
      -I*) test -f "${flag#-I}/Eigen/Core" && found=1 ;;
    esac
  done
  if (test $found = 0) then
    echo "WARNING: SPH-HYPDIFF needs the Eigen3 headers, Eigen/Core not found" \
         "via EIGEN_INC='$EIGEN_INC'; set EIGEN_INC=-I/path/to/eigen3 and reinstall"
  fi

  if (test -e ../Makefile.package) then
    sed -i -e 's/\$(sph_hypdiff_SYSINC) //g' ../Makefile.package
    sed -i -e 's|^PKG_SYSINC =[ \t]*|&$(sph_hypdiff_SYSINC) |' ../Makefile.package
  fi

  if (test -e ../Makefile.package.settings) then
    sed -i -e '/^sph_hypdiff_SYSINC[ \t]*=.*$/d' ../Makefile.package.settings
    # text for sed's i/a command: one line, backslashes doubled
    raw=$(printf '%s' "sph_hypdiff_SYSINC = $EIGEN_INC" | tr '\n' ' ' | \
          sed -e 's/[ \t]*$//')
    line=$(printf '%s\n' "$raw" | sed -e 's/\\/\\\\/g')
    nlines=$(wc -l < ../Makefile.package.settings)
    if (test $nlines -ge 4) then
      # multiline form needed for BSD sed on Macs
      sed -i -e '4 i \
'"$line"'
' ../Makefile.package.settings
    elif (test -s ../Makefile.package.settings) then
      sed -i -e '$ a \
'"$line"'
' ../Makefile.package.settings
    else
      printf '%s\n' "$raw" > ../Makefile.package.settings
    fi
  fi

elif (test $mode = 0) then

  if (test -e ../Makefile.package) then
    sed -i -e 's/\$(sph_hypdiff_SYSINC) //g' ../Makefile.package
  fi

  if (test -e ../Makefile.package.settings) then
    sed -i -e '/^sph_hypdiff_SYSINC[ \t]*=.*$/d' ../Makefile.package.settings
  fi

fi
