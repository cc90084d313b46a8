// mcvImageRowsFS.glsl -- which rows of the image a pass's targets hold, paired with the mapper's
// SetImageRowsShaderParameters(): all of them, or a tile-parallel rank's rows first, first +
// stride, ... (mcvImageRow). Included by the camera and sampling concerns, once.
#ifndef MCV_IMAGE_ROWS_FS_GLSL
#define MCV_IMAGE_ROWS_FS_GLSL

uniform int uImageFirstRow;
uniform int uImageRowStride;

// The image row of a target's row.
int mcvTargetImageRow(int row)
{
  return mcvImageRow(row, uImageFirstRow, uImageRowStride);
}

#endif
