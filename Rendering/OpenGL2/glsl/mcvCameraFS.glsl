// mcvCameraFS.glsl -- the camera concern of the GPU passes, paired with the mapper's
// SetCameraShaderParameters(): the frame of mcv::MakeCameraFrame and the image size.
#ifndef MCV_CAMERA_FS_GLSL
#define MCV_CAMERA_FS_GLSL
//MCV::ImageRows::Dec

uniform vec3 uEye;
uniform vec3 uForward;
uniform vec3 uRight;
uniform vec3 uUp;
uniform float uHalfHeight;
uniform float uAspect;
uniform int uParallel;
uniform vec2 uImageSize;
// The renderer's props drawn before the volume (its opaque and translucent passes): their
// camera-space depth per pixel, the largest float where none was drawn; read only in a render
// window (uSceneDepthOn), where they hide the volume behind them (Documentation/VTKMapper.md).
uniform sampler2D uSceneDepth;
uniform int uSceneDepthOn;
uniform vec2 uSceneDepthScale; // its pixels per target pixel (above 1 in an interactive frame)

// The pixel-centre camera ray of a target's fragment, as the reference casts it.
void mcvCameraRay(vec2 fragCoord, MCV_OUT(vec3) origin, MCV_OUT(vec3) dir)
{
  vec2 pixelCentre = vec2(fragCoord.x, float(mcvTargetImageRow(int(fragCoord.y))) + 0.5f);
  vec2 plane = mcvImagePlanePoint(pixelCentre, uImageSize, uHalfHeight, uAspect);
  origin = uEye;
  dir = uForward;
  if (uParallel != 0)
  {
    origin = uEye + plane.x * uRight + plane.y * uUp;
  }
  else
  {
    dir = normalize(uForward + plane.x * uRight + plane.y * uUp);
  }
}

// How far along the pixel's ray `dir` the props drawn before the volume lie: their camera-space
// depth over the ray's cosine to the view direction (1 for a parallel camera's rays).
float mcvSceneDepthLimit(vec2 fragCoord, vec3 dir)
{
  if (uSceneDepthOn == 0)
  {
    return 3.4e38f;
  }
  vec2 pixel = vec2(fragCoord.x, float(mcvTargetImageRow(int(fragCoord.y))) + 0.5f);
  ivec2 px = ivec2(pixel * uSceneDepthScale);
  return texelFetch(uSceneDepth, px, 0).r / dot(dir, uForward);
}

// v at a world point: towards the eye, or against the view direction of a parallel camera.
vec3 mcvViewDirection(vec3 position)
{
  return uParallel != 0 ? -uForward : normalize(uEye - position);
}

#endif
