<!-- tabletop: the Franka Panda must move a blocking cube aside before it can put a cube in a tray.

     A 5 cm cube `target` stands on the table with a second 5 cm cube, `blocker`, on top of it: nothing
     can grasp the target from above until the blocker is gone. The blocker can go on either of two
     pads (`pad_a`, `pad_b`); the target goes into the tray. Two plans, both played out in physics.

     The benchmark's format (Lagriffoul et al., RA-L 2018): poses are 3x4 row-major R | t matrices in
     metres, grasp templates are a PR2 gripper frame (x: approach, y: closing) in the object's frame,
     placement regions (sssp) bound where an object's origin may go, in the support's frame. Every
     body's origin is at the bottom centre of its mesh (the table's at the centre of its top).
     <mass> is physplan's addition to the format (the benchmark gives none). The meshes are boxes,
     written by physplan_tamp.meshes.box_obj. The Panda's base is given: on the table, at the origin. -->
<problem>
   <objects>

      <obj>
         <name>table</name>
         <geom>table.obj</geom>
         <pose>1 0 0 0.4  0 1 0 0  0 0 1 0</pose>
         <moveable>false</moveable>
         <sssp>
            <xmin>-0.2</xmin><xmax>0.45</xmax>
            <ymin>-0.55</ymin><ymax>0.55</ymax>
            <zmin>0.0</zmin><zmax>0.0</zmax>
         </sssp>
         <attachments><name>target</name><name>tray</name><name>pad_a</name><name>pad_b</name></attachments>
      </obj>

      <obj>
         <name>target</name>
         <geom>cube.obj</geom>
         <pose>1 0 0 0.5  0 1 0 -0.15  0 0 1 0</pose>
         <moveable>true</moveable>
         <mass>0.1</mass>
         <grasps>
            <gc type="top">
               <template>0 0 -1 0  0 -1 0 0  -1 0 0 0.03</template>
               <axis>0 0 1</axis>
            </gc>
         </grasps>
         <sssp>
            <xmin>0</xmin><xmax>0</xmax>
            <ymin>0</ymin><ymax>0</ymax>
            <zmin>0.05</zmin><zmax>0.05</zmax>
         </sssp>
         <sop>
            <template>1 0 0  0 1 0  0 0 1</template>
            <axis>0 0 1</axis>
            <distance>0</distance>
         </sop>
         <attachments><name>blocker</name></attachments>
      </obj>

      <obj>
         <name>blocker</name>
         <geom>cube.obj</geom>
         <pose>1 0 0 0.5  0 1 0 -0.15  0 0 1 0.05</pose>
         <moveable>true</moveable>
         <mass>0.1</mass>
         <grasps>
            <gc type="top">
               <template>0 0 -1 0  0 -1 0 0  -1 0 0 0.03</template>
               <axis>0 0 1</axis>
            </gc>
         </grasps>
         <sop>
            <template>1 0 0  0 1 0  0 0 1</template>
            <axis>0 0 1</axis>
            <distance>0</distance>
         </sop>
      </obj>

      <obj>
         <name>tray</name>
         <geom>tray.obj</geom>
         <pose>1 0 0 0.45  0 1 0 0.3  0 0 1 0</pose>
         <moveable>false</moveable>
         <sssp>
            <xmin>-0.05</xmin><xmax>0.05</xmax>
            <ymin>-0.05</ymin><ymax>0.05</ymax>
            <zmin>0.01</zmin><zmax>0.01</zmax>
         </sssp>
      </obj>

      <obj>
         <name>pad_a</name>
         <geom>pad.obj</geom>
         <pose>1 0 0 0.3  0 1 0 -0.4  0 0 1 0</pose>
         <moveable>false</moveable>
         <sssp>
            <xmin>-0.04</xmin><xmax>0.04</xmax>
            <ymin>-0.04</ymin><ymax>0.04</ymax>
            <zmin>0.01</zmin><zmax>0.01</zmax>
         </sssp>
      </obj>

      <obj>
         <name>pad_b</name>
         <geom>pad.obj</geom>
         <pose>1 0 0 0.65  0 1 0 0.05  0 0 1 0</pose>
         <moveable>false</moveable>
         <sssp>
            <xmin>-0.04</xmin><xmax>0.04</xmax>
            <ymin>-0.04</ymin><ymax>0.04</ymax>
            <zmin>0.01</zmin><zmax>0.01</zmax>
         </sssp>
      </obj>

   </objects>

   <robots>
      <robot>
         <name>panda</name>
         <basepose>1 0 0 0  0 1 0 0  0 0 1 0</basepose>
         <movebase>false</movebase>
      </robot>
   </robots>
</problem>
