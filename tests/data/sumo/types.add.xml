<additional>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" height="1.5"/>
</additional>
