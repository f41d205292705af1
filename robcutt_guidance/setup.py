from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'robcutt_guidance'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    tests_require=['pytest'],
    zip_safe=True,
    maintainer='robcutt developers',
    maintainer_email='robcutt@example.org',
    description=('Helical path generation (Algorithm 1) and LOS guidance (Algorithm 2) '
                 'for RobCutt-II.'),
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'path_generator = robcutt_guidance.nodes.entry:path_generator',
            'guidance = robcutt_guidance.nodes.entry:guidance',
            'markers = robcutt_guidance.nodes.entry:markers',
        ],
    },
)
