#!/usr/bin/env python3
"""Writes the bad-input corpus of wbc-codegen from robots/hyq/hyq.urdf.

Each case is the valid HyQ URDF with one defect; <case>.expect holds the text
the error message must contain (first line "rc=N" if the exit code is not 1),
<case>.args extra command-line arguments. Regenerate: python3 make_bad.py
"""
import os, re

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = open(os.path.join(HERE, "..", "..", "..", "robots", "hyq", "hyq.urdf")).read()


def sub(text, old, new, count=1):
    assert old in text, old
    return text.replace(old, new, count)


def joint_block(name):
    m = re.search(r'  <joint name="%s".*?</joint>\n' % name, SRC, re.S)
    return m.group(0)


def link_block(name):
    m = re.search(r'  <link name="%s">.*?</link>\n' % name, SRC, re.S)
    return m.group(0)


END = "</robot>\n"
cases = {}

cases["malformed_xml"] = (SRC[: len(SRC) // 2], ["malformed XML", "Line number"], "")
cases["missing_foot"] = (SRC, ["foot link 'XX_foot' not found"], "--feet LF_foot,RF_foot,LH_foot,XX_foot")
cases["kinematic_loop"] = (
    sub(SRC, END, '  <joint name="loop_joint" type="fixed">\n    <parent link="RF_shank"/>\n'
        '    <child link="LF_foot"/>\n    <origin xyz="0 0 0" rpy="0 0 0"/>\n  </joint>\n' + END),
    ["kinematic loop", "'LF_foot'", "loop_joint"], "")
cases["several_roots"] = (sub(SRC, END, '  <link name="stray_link"/>\n' + END), ["URDF parser", "Two root links", "stray_link"], "")
cases["prismatic_joint"] = (
    sub(SRC, '<joint name="LF_KFE" type="revolute">', '<joint name="LF_KFE" type="prismatic">'),
    ["joint 'LF_KFE'", "prismatic", "not supported"], "")
cases["planar_joint"] = (
    sub(SRC, '<joint name="RH_HFE" type="revolute">', '<joint name="RH_HFE" type="planar">'),
    ["joint 'RH_HFE'", "planar", "not supported"], "")
cases["floating_joint"] = (
    sub(SRC, END, '  <link name="world"/>\n  <joint name="world_to_base" type="floating">\n'
        '    <parent link="world"/>\n    <child link="base"/>\n  </joint>\n' + END),
    ["joint 'world_to_base'", "floating", "not supported"], "")
cases["negative_mass"] = (
    SRC.replace(link_block("LF_thigh"), link_block("LF_thigh").replace('<mass value="3.0"/>', '<mass value="-3.0"/>')),
    ["link 'LF_thigh'", "negative mass"], "")
cases["zero_mass_subtree"] = (
    SRC.replace(link_block("LH_shank"),
                re.sub(r'<inertia [^>]*/>', '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>',
                       link_block("LH_shank").replace('<mass value="0.9"/>', '<mass value="0.0"/>'))),
    ["joint 'LH_KFE'", "zero total mass"], "")
cases["inertia_not_psd"] = (
    SRC.replace(link_block("RF_hip"), link_block("RF_hip").replace('ixy="-0.0005"', 'ixy="-0.05"')),
    ["link 'RF_hip'", "not positive semi-definite"], "")
cases["eleven_joints"] = (
    sub(SRC, '<joint name="RH_KFE" type="revolute">', '<joint name="RH_KFE" type="fixed">'),
    ["found 11 actuated joints", "exactly 12"], "")
tail = ('  <link name="tail">\n    <inertial>\n      <origin xyz="-0.1 0 0" rpy="0 0 0"/>\n'
        '      <mass value="0.5"/>\n      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>\n'
        '    </inertial>\n  </link>\n  <joint name="tail_joint" type="revolute">\n    <parent link="base"/>\n'
        '    <child link="tail"/>\n    <origin xyz="-0.5 0 0" rpy="0 0 0"/>\n    <axis xyz="0 1 0"/>\n'
        '    <limit lower="-1" upper="1" effort="10" velocity="10"/>\n  </joint>\n')
cases["thirteen_joints"] = (sub(SRC, END, tail + END), ["found 13 actuated joints", "tail_joint", "exactly 12"], "")
sensor = ('  <link name="LF_shin_sensor"/>\n  <joint name="LF_shin_sensor_joint" type="fixed">\n'
          '    <parent link="LF_shank"/>\n    <child link="LF_shin_sensor"/>\n'
          '    <origin xyz="0 -0.1 0" rpy="0 0 0"/>\n  </joint>\n')
cases["feet_not_detectable"] = (sub(SRC, END, sensor + END), ["cannot detect the feet", "LF_shin_sensor", "--feet"],
                                "--feet-detect")
tri = link_block("LF_hip").replace('ixx="0.006" ixy="0.0005" ixz="0.0002" iyy="0.008" iyz="-0.0003" izz="0.007"',
                                   'ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.01"')
cases["triangle_strict"] = (SRC.replace(link_block("LF_hip"), tri),
                            ["link 'LF_hip'", "triangle inequality", "--strict"], "--strict")
# Not an error: the same inertia without --strict warns and generates.
cases["triangle_warns"] = (SRC.replace(link_block("LF_hip"), tri),
                           ["rc=0", "warning: link 'LF_hip'", "triangle inequality"], "")

for name, (text, expect, args) in sorted(cases.items()):
    assert text != SRC or args, name
    with open(os.path.join(HERE, name + ".urdf"), "w") as f:
        f.write(text)
    with open(os.path.join(HERE, name + ".expect"), "w") as f:
        f.write("\n".join(expect) + "\n")
    if args and args != "--feet-detect":
        with open(os.path.join(HERE, name + ".args"), "w") as f:
            f.write(args + "\n")
    print("wrote", name)
