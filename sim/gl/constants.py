"""``GL_*`` constants: OpenGL's enum values (so PyOpenGL code ports with few
edits), the seed's EXT constants (values ours: the paper gives none), and
the tables that map OpenGL parameter names onto pfman parameter names.

glMaterial's OpenGL names set the parameters of the OpenGL shader
(pfman/corpus/opengl.pf) -- and of any shader that uses the same names
(seed 4.2); glLight's set those of the OpenGL light (opengl_light.pf).
glColor, glNormal and glTexCoord set Cs (and Os from the alpha), N and s, t
(seed 4.2's parameter-name equivalents).
"""
from __future__ import annotations

GL_FALSE, GL_TRUE = 0, 1
GL_NONE = 0
GL_NO_ERROR = 0

# primitives
GL_POINTS = 0x0000
GL_LINES = 0x0001
GL_TRIANGLES = 0x0004
GL_TRIANGLE_STRIP = 0x0005
GL_TRIANGLE_FAN = 0x0006
GL_QUADS = 0x0007
GL_QUAD_STRIP = 0x0008
GL_POLYGON = 0x0009

# glClear
GL_DEPTH_BUFFER_BIT = 0x0100
GL_COLOR_BUFFER_BIT = 0x4000

# capabilities
GL_CULL_FACE = 0x0B44
GL_LIGHTING = 0x0B50
GL_COLOR_MATERIAL = 0x0B57
GL_DEPTH_TEST = 0x0B71
GL_NORMALIZE = 0x0BA1
GL_TEXTURE_2D = 0x0DE1
GL_LIGHT0 = 0x4000
GL_LIGHT1 = 0x4001
GL_LIGHT2 = 0x4002
GL_LIGHT3 = 0x4003
GL_LIGHT4 = 0x4004
GL_LIGHT5 = 0x4005
GL_LIGHT6 = 0x4006
GL_LIGHT7 = 0x4007
GL_MAX_LIGHTS = 8

# depth functions
GL_NEVER = 0x0200
GL_LESS = 0x0201
GL_EQUAL = 0x0202
GL_LEQUAL = 0x0203
GL_GREATER = 0x0204
GL_NOTEQUAL = 0x0205
GL_GEQUAL = 0x0206
GL_ALWAYS = 0x0207
DEPTH_FUNC_NAMES = {GL_NEVER: "NEVER", GL_LESS: "LESS", GL_LEQUAL: "LEQUAL",
                    GL_GREATER: "GREATER", GL_GEQUAL: "GEQUAL", GL_ALWAYS: "ALWAYS",
                    GL_EQUAL: "EQUAL", GL_NOTEQUAL: "NOTEQUAL"}

# faces
GL_FRONT = 0x0404
GL_BACK = 0x0405
GL_FRONT_AND_BACK = 0x0408
GL_CW = 0x0900
GL_CCW = 0x0901

# matrices
GL_MATRIX_MODE = 0x0BA0
GL_VIEWPORT = 0x0BA2
GL_MODELVIEW_MATRIX = 0x0BA6
GL_PROJECTION_MATRIX = 0x0BA7
GL_TEXTURE_MATRIX = 0x0BA8
GL_MODELVIEW = 0x1700
GL_PROJECTION = 0x1701
GL_TEXTURE = 0x1702

# lights and materials
GL_AMBIENT = 0x1200
GL_DIFFUSE = 0x1201
GL_SPECULAR = 0x1202
GL_POSITION = 0x1203
GL_SPOT_DIRECTION = 0x1204
GL_SPOT_EXPONENT = 0x1205
GL_SPOT_CUTOFF = 0x1206
GL_CONSTANT_ATTENUATION = 0x1207
GL_LINEAR_ATTENUATION = 0x1208
GL_QUADRATIC_ATTENUATION = 0x1209
GL_EMISSION = 0x1600
GL_SHININESS = 0x1601
GL_AMBIENT_AND_DIFFUSE = 0x1602
GL_LIGHT_MODEL_LOCAL_VIEWER = 0x0B51
GL_LIGHT_MODEL_TWO_SIDE = 0x0B52
GL_LIGHT_MODEL_AMBIENT = 0x0B53

# pixel formats and types
GL_UNSIGNED_BYTE = 0x1401
GL_FLOAT = 0x1406
GL_RED = 0x1903
GL_RGB = 0x1907
GL_RGBA = 0x1908
GL_LUMINANCE = 0x1909
FORMAT_CHANNELS = {GL_RED: 1, GL_LUMINANCE: 1, GL_RGB: 3, GL_RGBA: 4}
TYPE_BYTES = {GL_UNSIGNED_BYTE: 1, GL_FLOAT: 4}

# the seed's extensions (section 4); the values are ours
GL_MATERIAL_EXT = 0x8E01
GL_BOUND_MATERIAL_EXT = 0x8E02
#: The shader ID of the OpenGL shader (seed 4.2): the current shader when no
#: glShaderEXT was called.  With GL_LIGHTING disabled it draws with the
#: unlit ``constant`` surface (ID ``GL_OPENGL_UNLIT_SHADER_EXT``) instead.
GL_OPENGL_SHADER_EXT = 1
GL_OPENGL_UNLIT_SHADER_EXT = 2

#: Texture memory per node (seed 6.3: 64 megabytes).
TEXTURE_MEMORY_BYTES = 64 * 1024 * 1024

#: glMaterial's OpenGL names -> the shader parameter(s) they set.
MATERIAL_PARAMETERS = {
    GL_AMBIENT: ("gl_ambient",), GL_DIFFUSE: ("gl_diffuse",), GL_SPECULAR: ("gl_specular",),
    GL_EMISSION: ("gl_emission",), GL_SHININESS: ("gl_shininess",),
    GL_AMBIENT_AND_DIFFUSE: ("gl_ambient", "gl_diffuse"),
}
#: glLight's OpenGL names -> the OpenGL light's parameter.
LIGHT_PARAMETERS = {
    GL_AMBIENT: "gl_ambient", GL_DIFFUSE: "gl_diffuse", GL_SPECULAR: "gl_specular",
    GL_POSITION: "gl_position", GL_SPOT_DIRECTION: "gl_spot_direction",
    GL_SPOT_EXPONENT: "gl_spot_exponent", GL_SPOT_CUTOFF: "gl_spot_cos_cutoff",
    GL_CONSTANT_ATTENUATION: "gl_constant_attenuation",
    GL_LINEAR_ATTENUATION: "gl_linear_attenuation",
    GL_QUADRATIC_ATTENUATION: "gl_quadratic_attenuation",
}
#: OpenGL colours are RGBA: a 4-value glMaterialfv / glLightfv of these drops alpha.
RGBA_NAMES = (GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR, GL_EMISSION, GL_AMBIENT_AND_DIFFUSE)
