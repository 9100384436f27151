# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""ament_python package definition of attitude_sim."""

from glob import glob
import os

from setuptools import find_packages, setup

package_name = 'attitude_sim'


def _version():
    with open(os.path.join(os.path.dirname(__file__), package_name, '__init__.py')) as f:
        for line in f:
            if line.startswith('__version__'):
                return line.split('=')[1].strip().strip("'")
    raise RuntimeError('no __version__')


def _pins(name):
    """Return the pinned requirements of ``requirements-NAME.txt`` (an extra), no comments."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), f'requirements-{name}.txt')
    if not os.path.exists(path):   # a build from a copy without them: no extras
        return []
    with open(path) as f:
        return [line.strip() for line in f if line.strip() and not line.startswith('#')]


setup(
    name=package_name,
    version=_version(),
    packages=find_packages(exclude=['test']),
    package_data={'attitude_sim': ['py.typed'], 'attitude_sim.node': ['fastdds_lockstep.xml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/config/scenarios', glob('config/scenarios/*.yaml')),
        ('share/' + package_name + '/config/campaigns', glob('config/campaigns/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='attitude_sim maintainers',
    maintainer_email='attitude-sim@example.com',
    description='Spacecraft attitude simulator after Wie Chapter 6, with MCAP recording.',
    license='Apache-2.0',
    extras_require={'campaign': _pins('campaign'), 'test': _pins('campaign') + _pins('test')},
    entry_points={
        'console_scripts': [
            'attitude_sim_node = attitude_sim.node.sim_node:main',
            'attitude_sim_example_controller = attitude_sim.node.example_controller:main',
            'attitude_sim_adcs = attitude_sim.node.adcs_node:main',
            'attitude_sim_check = attitude_sim.check.checker:main',
            'attitude_sim_replay = attitude_sim.node.replay:main',
            'attitude_sim_fleet = attitude_sim.node.fleet:main',
            'attitude_sim_sweep = attitude_sim.sweep:main',
            'attitude_sim_demo = attitude_sim.demo:main',
            'attitude_sim_campaign = attitude_sim.campaign.run:main',
        ],
        'pytest11': [
            'attitude_sim = attitude_sim.pytest_plugin',
        ],
    },
)
