# PyInstaller spec for Frustum: a one-folder bundle (starts faster than one-file).
# Portable: every path comes from SPECPATH, so the same command builds on Linux, Windows and
# macOS:  pyinstaller --noconfirm packaging/frustum.spec
import re
import sys
from pathlib import Path

from PyInstaller.utils.hooks import collect_data_files, collect_submodules

ROOT = Path(SPECPATH).resolve().parent
VERSION = re.search(r'__version__ = "([^"]+)"', (ROOT / "renderer" / "__init__.py").read_text()).group(1)

hiddenimports = (
    collect_submodules("app") + collect_submodules("widgets") + collect_submodules("renderer")
    + collect_submodules("OpenGL.platform") + collect_submodules("OpenGL.arrays")
    + collect_submodules("OpenGL.EGL") + collect_submodules("OpenGL.raw.EGL")
    + ["OpenGL.GL", "OpenGL.GL.shaders", "PySide6.QtOpenGL", "PySide6.QtOpenGLWidgets"]
    # what trimesh imports lazily, inside its loaders, for the formats the import dialog offers
    + collect_submodules("collada") + collect_submodules("networkx")
    + collect_submodules("manifold3d")  # CSG booleans
    + ["lxml.etree", "charset_normalizer"]
)
datas = (
    collect_data_files("renderer", includes=["gl/shaders/*", "gl/shaders/chunks/*"])
    + collect_data_files("resources", includes=["icons/*.png"])
    + collect_data_files("trimesh", includes=["resources/**/*"])
    + collect_data_files("collada")  # its XML schema, read when a .dae file is loaded
)
# Qt and Python modules Frustum never uses; the rest of PySide6-Essentials stays out too,
# since PyInstaller only collects the Qt modules that are imported.
EXCLUDES = [
    "PySide6.QtQml", "PySide6.QtQuick", "PySide6.QtQuickWidgets", "PySide6.QtQuickControls2",
    "PySide6.QtNetwork", "PySide6.QtSql", "PySide6.QtTest", "PySide6.QtXml", "PySide6.QtDesigner",
    "PySide6.QtHelp", "PySide6.QtUiTools", "PySide6.QtPdf", "PySide6.QtPdfWidgets",
    "PySide6.QtMultimedia", "PySide6.QtWebEngineCore", "PySide6.QtWebEngineWidgets",
    "PySide6.Qt3DCore", "PySide6.QtCharts", "PySide6.QtDataVisualization", "PySide6.QtConcurrent",
    "PySide6.QtPrintSupport", "PySide6.QtSvgWidgets", "PySide6.QtBluetooth", "PySide6.QtPositioning",
    "PySide6.QtSerialPort", "PySide6.QtRemoteObjects", "PySide6.QtScxml", "PySide6.QtSensors",
    "PyQt5", "PyQt6", "tkinter", "matplotlib", "IPython", "pytest", "pytestqt", "hypothesis",
    "pyqtgraph.opengl", "pyqtgraph.examples", "pyqtgraph.jupyter", "torch", "pandas", "sympy",
]

a = Analysis(
    [str(ROOT / "packaging" / "frustum_entry.py")],
    pathex=[str(ROOT)],
    datas=datas,
    hiddenimports=hiddenimports,
    excludes=EXCLUDES,
    noarchive=False,
)
# The GTK platform theme needs GTK, which Frustum does not use (Qt's own style is used instead).
a.binaries = [b for b in a.binaries if "platformthemes/libqgtk3" not in b[0].replace("\\", "/")]
pyz = PYZ(a.pure)
icon = None
if sys.platform == "win32" and (ROOT / "resources" / "icons" / "frustum.ico").exists():
    icon = str(ROOT / "resources" / "icons" / "frustum.ico")
exe = EXE(
    pyz, a.scripts, [], exclude_binaries=True, name="frustum", console=True, icon=icon,
    version=None, strip=False, upx=False,
)
coll = COLLECT(exe, a.binaries, a.datas, strip=False, upx=False, name="frustum")
if sys.platform == "darwin":
    app = BUNDLE(coll, name="Frustum.app", bundle_identifier="org.frustum.Frustum", version=VERSION)
