/*
 * polaroverture: differences between the supported FFmpeg versions
 * Copyright (c) 2026 the polaroverture developers
 *
 * This file is part of FFmpeg.
 *
 * FFmpeg is free software; you can redistribute it and/or
 * modify it under the terms of the GNU Lesser General Public
 * License as published by the Free Software Foundation; either
 * version 2.1 of the License, or (at your option) any later version.
 *
 * FFmpeg is distributed in the hope that it will be useful,
 * but WITHOUT ANY WARRANTY; without even the implied warranty of
 * MERCHANTABILITY or FITNESS FOR A PARTICULAR PURPOSE.  See the GNU
 * Lesser General Public License for more details.
 *
 * You should have received a copy of the GNU Lesser General Public
 * License along with FFmpeg; if not, write to the Free Software
 * Foundation, Inc., 51 Franklin Street, Fifth Floor, Boston, MA 02110-1301 USA
 */

#ifndef AVFILTER_POLAROVERTURE_COMPAT_H
#define AVFILTER_POLAROVERTURE_COMPAT_H

#include "version.h"

/* FFmpeg 8.0 (libavfilter 11) wrapped the public AVFilter in FFFilter. */
#if LIBAVFILTER_VERSION_MAJOR >= 11
#define PO_FILTER            FFFilter
#define PO_PUBLIC(field)     .p.field
#else
#define PO_FILTER            AVFilter
#define PO_PUBLIC(field)     .field
#endif

#endif /* AVFILTER_POLAROVERTURE_COMPAT_H */
