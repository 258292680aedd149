<problem>
   <objects>

      <obj>
         <name>stick_blue1</name>
         <geom>stick_blue.obj</geom>
         <pose>1.000 0.000 0.000 2.100 0.000 1.000 0.000 0.500 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_blue2</name>
         <geom>stick_blue.obj</geom>
         <pose>1.000 0.000 0.000 2.300 0.000 1.000 0.000 0.100 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_blue3</name>
         <geom>stick_blue.obj</geom>
         <pose>1.000 0.000 0.000 2.000 0.000 1.000 0.000 -0.100 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_blue4</name>
         <geom>stick_blue.obj</geom>
         <pose>1.000 0.000 0.000 -1.900 0.000 1.000 0.000 0.500 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_blue5</name>
         <geom>stick_blue.obj</geom>
         <pose>1.000 0.000 0.000 -2.300 0.000 1.000 0.000 0.400 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_blue6</name>
         <geom>stick_blue.obj</geom>
         <pose>1.000 0.000 0.000 -2.300 0.000 1.000 0.000 -0.400 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_blue7</name>
         <geom>stick_blue.obj</geom>
         <pose>1.000 0.000 0.000 -2.200 0.000 1.000 0.000 0.300 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_green1</name>
         <geom>stick_green.obj</geom>
         <pose>1.000 0.000 0.000 2.200 0.000 1.000 0.000 -0.300 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_green2</name>
         <geom>stick_green.obj</geom>
         <pose>1.000 0.000 0.000 1.900 0.000 1.000 0.000 -0.400 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_green3</name>
         <geom>stick_green.obj</geom>
         <pose>1.000 0.000 0.000 2.000 0.000 1.000 0.000 0.100 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_green4</name>
         <geom>stick_green.obj</geom>
         <pose>1.000 0.000 0.000 2.100 0.000 1.000 0.000 -0.200 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_green5</name>
         <geom>stick_green.obj</geom>
         <pose>1.000 0.000 0.000 -2.100 0.000 1.000 0.000 0.300 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_green6</name>
         <geom>stick_green.obj</geom>
         <pose>1.000 0.000 0.000 -1.900 0.000 1.000 0.000 0.300 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_green7</name>
         <geom>stick_green.obj</geom>
         <pose>1.000 0.000 0.000 -2.100 0.000 1.000 0.000 -0.200 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red1</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 2.000 0.000 1.000 0.000 0.600 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red2</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 2.300 0.000 1.000 0.000 -0.500 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red3</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 2.000 0.000 1.000 0.000 0.400 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red4</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 2.200 0.000 1.000 0.000 0.300 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red5</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 2.000 0.000 1.000 0.000 -0.300 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red6</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 1.900 0.000 1.000 0.000 -0.300 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red7</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 2.400 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red8</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 -2.000 0.000 1.000 0.000 0.600 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red9</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 -2.000 0.000 1.000 0.000 0.100 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red10</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 -2.000 0.000 1.000 0.000 0.100 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red11</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 -2.200 0.000 1.000 0.000 0.300 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red12</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 -2.100 0.000 1.000 0.000 -0.400 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red13</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 -2.000 0.000 1.000 0.000 -0.100 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>stick_red14</name>
         <geom>stick_red.obj</geom>
         <pose>1.000 0.000 0.000 -2.300 0.000 1.000 0.000 0.500 0.000 0.000 1.000 0.767</pose>
         <moveable>true</moveable>
         <grasps>
            <gc type="side">
               <template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>
               <axis>0.0 0.0 1.0</axis>
            </gc>
         </grasps>
         <sop>
            <template>1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0</template> <!-- all z-rotations of the -->
            <axis>0.0 0.0 1.0</axis>                                 <!-- "natural" position     -->
            <distance>0.0</distance>
         </sop>         
      </obj>

      <obj>
         <name>table1</name>
         <geom>table.obj</geom>
         <pose>-0.000 -1.000 0.000 2.200 1.000 -0.000 0.000 0.000 0.000 0.000 1.000 0.000</pose>
         <moveable>false</moveable>
         <sssp> <!-- sssp = horizontal rectangular region -->
            <xmin>-0.75</xmin><xmax>0.75</xmax>
            <ymin>-0.35</ymin><ymax>0.35</ymax>
            <zmin>0.767</zmin><zmax>0.767</zmax>
         </sssp>
         <attachments>
            <name>stick_blue1</name>
            <name>stick_blue2</name>
            <name>stick_blue3</name>
            <name>stick_green1</name>
            <name>stick_green2</name>
            <name>stick_green3</name>
            <name>stick_green4</name>
            <name>stick_red1</name>
            <name>stick_red2</name>
            <name>stick_red3</name>
            <name>stick_red4</name>
            <name>stick_red5</name>
            <name>stick_red6</name>
            <name>stick_red7</name>
         </attachments>
     </obj>

      <obj>
         <name>table2</name>
         <geom>table.obj</geom>
         <pose>0.000 -1.000 0.000 -2.200 1.000 -0.000 0.000 0.000 0.000 0.000 1.000 0.000</pose>
         <moveable>false</moveable>
         <sssp> <!-- sssp = horizontal rectangular region -->
            <xmin>-0.75</xmin><xmax>0.75</xmax>
            <ymin>-0.35</ymin><ymax>0.35</ymax>
            <zmin>0.767</zmin><zmax>0.767</zmax>
         </sssp>
         <attachments>
            <name>stick_blue4</name>
            <name>stick_blue5</name>
            <name>stick_blue6</name>
            <name>stick_blue7</name>
            <name>stick_green5</name>
            <name>stick_green6</name>
            <name>stick_green7</name>
            <name>stick_red8</name>
            <name>stick_red9</name>
            <name>stick_red10</name>
            <name>stick_red11</name>
            <name>stick_red12</name>
            <name>stick_red13</name>
            <name>stick_red14</name>
         </attachments>
     </obj>

      <obj>
         <name>table3</name>
         <geom>table.obj</geom>
         <pose>1.000 0.000 0.000 0.000 0.000 1.000 0.000 2.200 0.000 0.000 1.000 0.000</pose>
         <moveable>false</moveable>
         <sssp> <!-- sssp = horizontal rectangular region -->
            <xmin>-0.75</xmin><xmax>0.75</xmax>
            <ymin>-0.35</ymin><ymax>0.35</ymax>
            <zmin>0.767</zmin><zmax>0.767</zmax>
         </sssp>
     </obj>

      <obj>
         <name>table4</name>
         <geom>table.obj</geom>
         <pose>1.000 0.000 0.000 0.000 0.000 1.000 0.000 -2.200 0.000 0.000 1.000 0.000</pose>
         <moveable>false</moveable>
         <sssp> <!-- sssp = horizontal rectangular region -->
            <xmin>-0.75</xmin><xmax>0.75</xmax>
            <ymin>-0.35</ymin><ymax>0.35</ymax>
            <zmin>0.767</zmin><zmax>0.767</zmax>
         </sssp>
     </obj>

      <obj>
         <name>arena</name>
         <geom>arena.obj</geom>
         <pose>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.200</pose>
         <moveable>false</moveable>
     </obj>
   </objects>


   <robots>

      <robot>
         <name>pr2</name>
         <urdf>models/pr2.urdf</urdf> <!-- or some other format you may use -->
         <basepose>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 -0.670</basepose>
         <movebase>false</movebase> <!-- the base should not move -->
         <torso>0.1</torso>
         <left_arm>0.5 0.0 0.0 -0.16 0.0 -0.11 0.0</left_arm>
         <right_arm>-0.5 0.0 0.0 -0.16 0.0 -0.11 0.0</right_arm>
      </robot>

   </robots>


</problem>
