/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: HYPDIFF_PAIR_INLINE. The pair terms of every style sit in the innermost neighbour
   loops: they are forced inline (as SWIFT's always-inline IACT functions), so that no call is
   left in a hot loop (a non-inlined reconstruction cost the reconstructed hydro 9 %).
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_INLINE_H
#define LMP_HYPDIFF_INLINE_H

#if defined(__GNUC__)
#define HYPDIFF_PAIR_INLINE inline __attribute__((always_inline))
#else
#define HYPDIFF_PAIR_INLINE inline
#endif

#endif
